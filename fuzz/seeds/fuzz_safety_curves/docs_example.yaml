format: omniwbc-safety-curves/1
iso_default: true
transient_factor: 1
curves:
  - name: edge_hand_lab_2026
    primitive: edge
    region: hand
    source: "our drop tests"
    points: [[1, 0.9], [2, 0.7], [5, 0.45], [20, 0.25]]
