# coupling/: the mill case and, beside the charge and the liner, the run program. One target and
# one namespace per folder; dependencies read top-down:
#   app (tumbler_app, the `tumbler` program)        tumbler::coupling::app
#   signal (tumbler_signal: records, DAQ, compare)  tumbler::coupling::signal
#   io (tumbler_io: HDF5 result, VTK frames)        tumbler::coupling::io
#   exchange (tumbler_exchange: the coupler)        tumbler::coupling::exchange
#   analysis (tumbler_analysis: sensors, signals)   tumbler::coupling::analysis
#   case (tumbler_case: parameters, mill model)     tumbler::coupling::cases ("case" is a keyword)
# The mill model builder in case/ needs only the charge and meshes libraries, so the charge
# benchmark can use it in the lean build; everything else needs deal.II, HDF5 and VTK.
if(NOT TUMBLER_LEAN)
  find_package(fmt REQUIRED)  # here, so that every folder below sees its target
endif()
add_subdirectory(case)
if(NOT TUMBLER_LEAN)
  add_subdirectory(analysis)
  add_subdirectory(exchange)
  add_subdirectory(io)
  add_subdirectory(signal)
  add_subdirectory(app)
endif()
