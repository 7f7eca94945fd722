# Deployment assets (scenarios, DDS profiles, scripts) are files; the launcher and the scenario
# library are targets; datri-plot draws the figures.
add_subdirectory(plot)
add_subdirectory(launcher)
