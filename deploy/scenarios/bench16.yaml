# Load test of datri-channel: 16 agents at 30 Hz in real time, one 20 s episode
# (channel/node/bench_channel.sh plays the agents with datri-channel-load).
env:
  num_agents: 16
system:
  network: emulated
  dds: cyclonedds
  domain_id: 47
  policy: scripted
  episodes: 1
  time_scale: 1.0
  output: datri-out/bench16
  seed: 11
  settle_s: 2
