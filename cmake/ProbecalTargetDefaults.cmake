# probecal_target_defaults(<target>): warnings, Qt hygiene and optional sanitizers for one target.
# Everything is set per target (no global flags), so each option is visible where it applies.

set(_probecal_known_sanitizers address undefined leak thread)
foreach(_s IN LISTS PROBECAL_SANITIZERS)
  if(NOT _s IN_LIST _probecal_known_sanitizers)
    message(FATAL_ERROR "PROBECAL_SANITIZERS: unknown sanitizer '${_s}' "
                        "(known: ${_probecal_known_sanitizers})")
  endif()
endforeach()

function(probecal_target_defaults target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
    # GCC 12 reports std::string concatenation as overlapping memcpy (GCC bug 105651).
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
  target_compile_definitions(${target} PRIVATE QT_NO_KEYWORDS)
  if(PROBECAL_SANITIZERS)
    list(JOIN PROBECAL_SANITIZERS "," _list)
    target_compile_options(${target} PRIVATE -fsanitize=${_list} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${_list})
  endif()
  if(PROBECAL_BUILD_FUZZERS)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
