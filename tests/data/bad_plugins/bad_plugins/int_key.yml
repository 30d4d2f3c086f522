# a hyper-parameter named by a number
default:
  1: 0.001
