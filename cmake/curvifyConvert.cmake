# curvify_convert(TARGET name SOURCES a.glb b.obj ... OUTPUT_DIR dir
#                 [GEOMETRY hyperbolic] [RADIUS r | FIT d] [PLACEMENT object|world]
#                 [REFINE adaptive|uniform|none] [TOLERANCE eps] [FORMAT glb|gltf] [DRACO]
#                 [OPTIONS extra curvify flags...])
#
# Adds one build rule per asset (OUTPUT_DIR/<name>.<format>, re-run only when the asset or
# the converter changed, so Ninja and Make convert in parallel) and a target `name` that
# builds them all. The variable <name>_OUTPUTS lists the converted files.
function(curvify_convert)
  cmake_parse_arguments(CC "DRACO" "TARGET;OUTPUT_DIR;GEOMETRY;RADIUS;FIT;PLACEMENT;REFINE;TOLERANCE;FORMAT"
                        "SOURCES;OPTIONS" ${ARGN})
  if(NOT CC_TARGET OR NOT CC_SOURCES OR NOT CC_OUTPUT_DIR)
    message(FATAL_ERROR "curvify_convert: TARGET, SOURCES and OUTPUT_DIR are required")
  endif()
  if(CC_RADIUS AND CC_FIT)
    message(FATAL_ERROR "curvify_convert(${CC_TARGET}): RADIUS and FIT exclude each other")
  endif()
  if(NOT CC_FORMAT)
    set(CC_FORMAT glb)
  endif()
  set(flags)
  foreach(option GEOMETRY RADIUS FIT PLACEMENT REFINE TOLERANCE)
    if(CC_${option})
      string(TOLOWER ${option} name)
      list(APPEND flags --${name} ${CC_${option}})
    endif()
  endforeach()
  if(CC_DRACO)
    list(APPEND flags --draco)
  endif()
  list(APPEND flags ${CC_OPTIONS})

  if(TARGET curvify::converter)
    set(converter curvify::converter)
  else()
    set(converter curvify)  # inside curvify's own build tree
  endif()
  set(outputs)
  foreach(source IN LISTS CC_SOURCES)
    get_filename_component(source_path "${source}" ABSOLUTE)
    get_filename_component(stem "${source}" NAME_WE)
    set(output "${CC_OUTPUT_DIR}/${stem}.${CC_FORMAT}")
    add_custom_command(OUTPUT "${output}"
                       COMMAND ${CMAKE_COMMAND} -E make_directory "${CC_OUTPUT_DIR}"
                       COMMAND ${converter} "${source_path}" -o "${output}" --quiet ${flags}
                       DEPENDS "${source_path}" ${converter}
                       COMMENT "curvify ${stem}.${CC_FORMAT}"
                       VERBATIM)
    list(APPEND outputs "${output}")
  endforeach()
  add_custom_target(${CC_TARGET} ALL DEPENDS ${outputs})
  set(${CC_TARGET}_OUTPUTS ${outputs} PARENT_SCOPE)
endfunction()
