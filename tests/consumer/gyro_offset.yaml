# A short straight mission with a 10° gyro offset at 3 s (the consumer's input in check.sh).
mission: {kind: straight, duration_s: 10}
faults:
  - {type: gyro-offset, onset_s: 3, magnitude_deg: 10}
