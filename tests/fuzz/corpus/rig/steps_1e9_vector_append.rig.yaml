steps: 1e9
