structure:
  bars:
    stations:
      - {id: aft, position: 0.0, mass_per_length: 800.0, EA: 2.0e10}
      - {id: mid, position: 5.0, mass_per_length: 800.0, EA: 2.0e10}
      - {id: nose, position: 4.0}
