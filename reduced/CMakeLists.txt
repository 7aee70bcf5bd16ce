# The reduced model: 1-D axial drift-curvature transport in a spherical tumbler (docs/reduced-model.md).
add_library(reduced
  src/gsl_util.cpp
  src/geometry.cpp
  src/drift_table.cpp
  src/drift_table_hdf5.cpp
  src/closure.cpp
  src/transport.cpp
  src/state_drift.cpp
  src/discretisation.cpp
  src/cvode_integrator.cpp
  src/steady_state.cpp
  src/transient.cpp
  src/pattern.cpp
  src/prediction.cpp
  src/uncertainty.cpp
  src/output.cpp
  src/plot.cpp
)
target_include_directories(reduced PUBLIC include)
target_link_libraries(reduced
  PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixband_shared
         SUNDIALS::sunlinsolband_shared
  PRIVATE GSL::gsl h5 tumbler_warnings)
