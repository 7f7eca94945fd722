# Deployment assets (scenarios, DDS profiles, scripts) are files; the launcher and the scenario
# library are targets.
add_subdirectory(launcher)
