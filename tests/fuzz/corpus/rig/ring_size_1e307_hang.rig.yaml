ring: {size: 1e307}
