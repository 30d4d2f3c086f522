# an alias inside its own anchor: endless once expanded
default: &loop
  policy_kwargs: *loop
