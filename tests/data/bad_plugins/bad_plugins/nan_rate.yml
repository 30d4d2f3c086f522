default:
  learning_rate: .nan
