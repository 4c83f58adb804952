hallway: {dt: 0}
