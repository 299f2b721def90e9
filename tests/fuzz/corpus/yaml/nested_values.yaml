out: {a: 1}
plant: [x]
