# SPDX-License-Identifier: BSD-3-Clause
# cmake -DNM=nm -DOBJECT=file.o -DACCESSOR=symbol -P CheckKernelSymbols.cmake: fails unless the object's external
# definitions are the kernels' accessor (its mangled name), the exception personality reference the compiler adds
# to every C++ object, and templates instantiated for xsimd's avx2 tag or the avx tag it builds on (their names say
# so, and xsimd defines those tags only where the compiler targets them: no baseline code can be linked to them;
# an unoptimised build leaves avx ones).
if(NOT EXISTS "${OBJECT}")
    message(FATAL_ERROR "no object file '${OBJECT}' (built with another generator or layout?)")
endif()
execute_process(COMMAND "${NM}" --extern-only --defined-only "${OBJECT}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on '${OBJECT}'")
endif()
string(REPLACE "\n" ";" lines "${symbols}")
set(accessor FALSE)
foreach(line IN LISTS lines)
    if(line STREQUAL "" OR line MATCHES " V DW\\.ref\\.__gxx_personality_v0$" OR line MATCHES "4avx2E|3avxE")
        continue()
    endif()
    if(line MATCHES " T ${ACCESSOR}$")
        set(accessor TRUE)
        continue()
    endif()
    message(FATAL_ERROR "'${OBJECT}' defines '${line}' with external linkage: only the accessor ${ACCESSOR} may be")
endforeach()
if(NOT accessor)
    message(FATAL_ERROR "'${OBJECT}' does not define ${ACCESSOR}")
endif()
