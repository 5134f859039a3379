# A misspelt key: the consumer must report roverhm::ConfigError naming it.
mission: {kind: straight, duration_s: 10}
faults:
  - {type: gyro-offset, onset_s: 3, magnitud_deg: 10}
