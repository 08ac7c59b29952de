# python/: the Python module `aerosens` (docs/python.md), a pybind11 extension over the libraries.
# NO_EXTRAS: no link-time optimisation (the libraries are not LTO objects anyway), no strip.
pybind11_add_module(aerosens_python MODULE NO_EXTRAS aerosens_module.cc)
set_target_properties(aerosens_python PROPERTIES OUTPUT_NAME aerosens)
target_link_libraries(aerosens_python PRIVATE aerosens::core aerosens::sweeps aerosens::identification
                                             aerosens::reports
                                             $<BUILD_INTERFACE:aerosens_warnings>)
# The static libraries go into a shared object, so they are compiled as position-independent code;
# -fno-semantic-interposition keeps the calls inside them inlinable as in a non-PIC build.
foreach(lib IN ITEMS aerosens_core aerosens_sweeps aerosens_identification aerosens_reports)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()
# Installed into the prefix's site-packages of this Python version (PYTHONPATH=P/<that directory>).
set(AEROSENS_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
install(TARGETS aerosens_python LIBRARY DESTINATION ${AEROSENS_PYTHON_INSTALL_DIR})
