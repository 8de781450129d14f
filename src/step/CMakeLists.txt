# STEP through OpenCASCADE when it is installed (Debian
# libocct-data-exchange-dev); without it the stage says that STEP is not
# available. Its toolkits are found one by one: Debian's OpenCASCADE CMake
# package insists on the visualization and OCAF toolkits too.
set(RANGEBREP_OCCT_TOOLKITS TKSTEP TKSTEPBase TKXSBase TKShHealing TKTopAlgo
  TKGeomAlgo TKBRep TKGeomBase TKG3d TKG2d TKMath TKernel)
set(occt_found OFF)
if(RANGEBREP_WITH_STEP)
  find_path(RANGEBREP_OCCT_INCLUDE_DIR STEPControl_Writer.hxx
    PATH_SUFFIXES opencascade)
  set(occt_found ON)
  set(occt_libraries)
  foreach(toolkit ${RANGEBREP_OCCT_TOOLKITS})
    find_library(RANGEBREP_OCCT_${toolkit} ${toolkit})
    if(NOT RANGEBREP_OCCT_${toolkit})
      set(occt_found OFF)
    endif()
    list(APPEND occt_libraries ${RANGEBREP_OCCT_${toolkit}})
  endforeach()
  if(NOT RANGEBREP_OCCT_INCLUDE_DIR)
    set(occt_found OFF)
  endif()
endif()
if(occt_found)
  message(STATUS "rangebrep: STEP through OpenCASCADE (${RANGEBREP_OCCT_INCLUDE_DIR})")
  rangebrep_stage(step SOURCES step.cc step_faces.cc
    DEPENDS rangebrep_brep rangebrep_io
    PRIVATE_DEPENDS ${occt_libraries})
  target_include_directories(rangebrep_step SYSTEM PRIVATE
    ${RANGEBREP_OCCT_INCLUDE_DIR})
else()
  message(STATUS "rangebrep: no OpenCASCADE, so no STEP output")
  rangebrep_stage(step SOURCES step_unavailable.cc step_faces.cc
    DEPENDS rangebrep_brep rangebrep_io)
endif()
