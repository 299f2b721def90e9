nosuchkey: 1
