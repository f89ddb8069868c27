id: sim_tracks
source: simulation
frame_rate: 0.5
exit_line:
  axis: x
  position: 0.0
  direction: 1
first_frame_time: 540.1
made_from: tracks.nc
