# Fails the build if a packet renderer's object (x86-64-v4, x86-64-v3) defines any code symbol
# but its entry point: a weak out-of-line copy of a shared inline function compiled with AVX-512
# or AVX2 could be the copy the linker keeps for every caller, and older CPUs would then fault
# on it.
#   cmake -DOBJECTS=<object files> -P check_packet_symbols.cmake
find_program(NM nm REQUIRED)
foreach(object IN LISTS OBJECTS)
  execute_process(COMMAND ${NM} --defined-only --demangle ${object}
                  OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm failed on ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  foreach(line IN LISTS lines)
    # Global and weak code (T, W, i); local symbols cannot be picked, and data (the exception
    # tables' DW.ref personality, sanitizer globals) holds no instructions.
    if(line MATCHES "^[0-9a-f]+ [TWi] (.*)$")
      set(name "${CMAKE_MATCH_1}")
      if(NOT name MATCHES "^hvc::simd::render_tile_rows(_avx2)?\\(")
        message(FATAL_ERROR "the packet renderer's object exports '${name}': inline it "
                            "(flatten) or keep it out of packet_render.cpp")
      endif()
    endif()
  endforeach()
endforeach()
