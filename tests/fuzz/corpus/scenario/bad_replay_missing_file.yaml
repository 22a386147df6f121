# expect: motor.replay
# expect-text: no such recording
# A replayed motor whose recording does not exist.
scenario: bad
motor:
  replay: no/such/run.db
