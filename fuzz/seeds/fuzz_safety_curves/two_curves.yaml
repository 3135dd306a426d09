format: omniwbc-safety-curves/1
iso_default: false
transient_factor: 2
curves:
  - name: sphere_any
    primitive: sphere
    region: hand
    points: [[0.5, 2.0], [1, 2.0], [1.5, 0.1]]
  - name: flat_chest
    primitive: any
    region: chest
    points: [[1, 0.5], [100, 0.05]]
