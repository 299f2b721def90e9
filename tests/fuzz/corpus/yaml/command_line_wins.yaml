kmax: 9
