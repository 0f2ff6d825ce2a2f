# coupling/: the mill case and, beside the charge and the liner, the run program. One target and
# one namespace per folder; dependencies read top-down:
#   app (tumbler_app, the `tumbler` program)        tumbler::coupling::app
#   signal (tumbler_signal: records, DAQ, compare)  tumbler::coupling::signal
#   io (tumbler_io: HDF5 result, VTK frames)        tumbler::coupling::io
#   exchange (tumbler_exchange: the coupler)        tumbler::coupling::exchange
#   analysis (tumbler_analysis: sensors, signals)   tumbler::coupling::analysis
#   case (tumbler_case: parameters, mill model)     tumbler::coupling::cases ("case" is a keyword)
# The case (parameters and the mill model builder) needs only the charge, meshes and the
# structure's material laws, so it builds in the lean build too; everything else needs deal.II,
# HDF5 and VTK.
find_package(fmt REQUIRED)  # here, so that every folder below sees its target
add_subdirectory(case)
if(NOT TUMBLER_LEAN)
  add_subdirectory(analysis)
  add_subdirectory(exchange)
  add_subdirectory(io)
  add_subdirectory(signal)
  add_subdirectory(app)
endif()
