# a Python object tag: never constructed
default:
  learning_rate: !!python/object/apply:os.system ["echo pwned"]
