# Layer rules the build enforces (README.md, "Layers"): the core library and the offline tools
# (hvcast-render, hvcast-bench, hvcast-inspect, hvcast-sonify) never link gRPC, and the thin
# clients never link the renderer. Checked over each target's transitive link libraries at
# configure time, so a CMake edit that breaks a rule fails the build, naming the target.

# Every target `target` links, directly or through others, into the variable `out`.
function(hvcast_link_closure target out)
  set(seen)
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(NOT TARGET "${t}")
      continue()
    endif()
    get_target_property(real "${t}" ALIASED_TARGET)
    if(real)
      set(t "${real}")
    endif()
    if("${t}" IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${t}")
    foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(libs "${t}" ${prop})
      if(libs)
        foreach(lib ${libs})
          # $<LINK_ONLY:x> and the like: the target inside.
          string(REGEX REPLACE "^\\$<[A-Z_]+:(.*)>$" "\\1" lib "${lib}")
          list(APPEND todo "${lib}")
        endforeach()
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Fails the configuration when `target` links any of the targets after FORBIDDEN.
function(hvcast_forbid_links target why)
  hvcast_link_closure(${target} closure)
  foreach(bad ${ARGN})
    get_target_property(real "${bad}" ALIASED_TARGET)
    if(NOT real)
      set(real "${bad}")
    endif()
    if("${real}" IN_LIST closure)
      message(FATAL_ERROR "layer rule broken: ${target} links ${bad} (${why})")
    endif()
  endforeach()
endfunction()

foreach(t hvcast_core hvcast-render hvcast-bench hvcast-inspect hvcast-sonify)
  hvcast_forbid_links(${t} "core and the offline tools take the scene schema, never the service"
    hvcast::proto PkgConfig::GRPCPP)
endforeach()
foreach(t hvcast-client hvcast-web)
  hvcast_forbid_links(${t} "a thin client never links the renderer" hvcast::core hvcast::kernels)
endforeach()
