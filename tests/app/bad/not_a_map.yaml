# expect: must be a map
- just
- a list
