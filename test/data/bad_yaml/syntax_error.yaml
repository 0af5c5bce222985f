zones: {warning: 0.1, yellow: 0.05, red: 0.003}
segments:
  - link: column
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, 0.3], radius: 0.06
  - link: body
