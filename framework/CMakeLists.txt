# Three libraries, dependencies one way (docs/decisions.md, "Two layers"):
#   core (libmillsim)     the kernel and the plugin API: scene, contacts, params, registry, step
#                         loop, plugin interfaces and kits; its headers are what plugins include
#   io   (libmillsim_io)  HDF5 and VTK file helpers for the application and for plugins that write
#   app  (libmillsim_app) bodies, mills and liners, scenario files, state files, run driver,
#                         report, time-step advisor, and the `millsim` command line
# A test (unit: "core sources include only core headers") keeps core free of io, app and plugins.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(app)
