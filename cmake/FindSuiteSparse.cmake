# Finds the SuiteSparse components ocpbench uses (Debian's libsuitesparse-dev 5.x ships no CMake
# config). Defines imported targets SuiteSparse::<component> for each found component and
# SuiteSparse_FOUND when all requested components (default: cholmod umfpack ldl klu amd) exist.
include(FindPackageHandleStandardArgs)

if(NOT SuiteSparse_FIND_COMPONENTS)
  set(SuiteSparse_FIND_COMPONENTS cholmod umfpack ldl klu amd)
endif()

find_path(SuiteSparse_INCLUDE_DIR NAMES SuiteSparse_config.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_config_LIBRARY NAMES suitesparseconfig)

set(_ss_required SuiteSparse_INCLUDE_DIR SuiteSparse_config_LIBRARY)
foreach(component IN LISTS SuiteSparse_FIND_COMPONENTS)
  find_library(SuiteSparse_${component}_LIBRARY NAMES ${component})
  list(APPEND _ss_required SuiteSparse_${component}_LIBRARY)
endforeach()
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS ${_ss_required})

if(SuiteSparse_FOUND)
  if(NOT TARGET SuiteSparse::config)
    add_library(SuiteSparse::config UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::config PROPERTIES IMPORTED_LOCATION "${SuiteSparse_config_LIBRARY}"
                          INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  endif()
  foreach(component IN LISTS SuiteSparse_FIND_COMPONENTS)
    if(NOT TARGET SuiteSparse::${component})
      add_library(SuiteSparse::${component} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${component} PROPERTIES
                            IMPORTED_LOCATION "${SuiteSparse_${component}_LIBRARY}"
                            INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
                            INTERFACE_LINK_LIBRARIES SuiteSparse::config)
    endif()
  endforeach()
endif()
