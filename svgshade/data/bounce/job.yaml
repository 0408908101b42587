# The bundled demo job: one click on frame 1 shades the whole bounce while the sun sinks.
frames: frames/ball_*.svg
output: out
light:
  keyframes:
    - {frame: 1, sun: {azimuth: 135, elevation: 60}}
    - {frame: 12, sun: {azimuth: 135, elevation: 20}}
shades:
  - name: ball
    seeds:
      - {frame: 1, at: [100, 75]}
    color: "#3a1d2a"
    opacity: 0.45
