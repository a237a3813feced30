ring: {count: 1000000000}
