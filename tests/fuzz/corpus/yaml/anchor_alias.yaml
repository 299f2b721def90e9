base: &b 5
N: *b
