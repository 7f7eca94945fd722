# The smoke scenario on Cyclone DDS.
env:
  num_agents: 2
  episode_s: 5.0
system:
  network: emulated
  dds: cyclonedds
  domain_id: 42
  policy: scripted
  episodes: 2
  time_scale: 4.0
  output: datri-out/smoke_cyclonedds
  seed: 7
