channels:
  x: {stiffness: 1.2, damping: 2.1, stiffness_se: 0.01}
  y: {stiffness: 1.1, damping: 2.0, stiffness_se: 0.01}
  z: {stiffness: 2.0, damping: 3.1, stiffness_se: 0.01}
  heading: {stiffness: 0.9, damping: 1.5, stiffness_se: 0.01}
