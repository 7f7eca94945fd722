# Deployment assets (scenarios, DDS profiles, scripts) are files, not targets.
