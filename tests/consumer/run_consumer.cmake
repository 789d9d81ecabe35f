# Configures, builds and runs the consumer project. MODE=install installs lbdem into a prefix
# first and finds it with find_package; MODE=subdirectory adds the source tree directly.
file(REMOVE_RECURSE ${WORK})
set(_src ${CMAKE_CURRENT_LIST_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
if(MODE STREQUAL "install")
  run(${CMAKE_COMMAND} -S ${LBDEM_SOURCE} -B ${WORK}/lbdem-build -DCMAKE_CXX_COMPILER=${CXX}
      -DLBDEM_BUILD_TESTS=OFF -DLBDEM_BUILD_EXAMPLES=OFF -DLBDEM_BUILD_BENCHMARKS=OFF
      -DCMAKE_INSTALL_PREFIX=${WORK}/prefix)
  run(${CMAKE_COMMAND} --install ${WORK}/lbdem-build)
  run(${CMAKE_COMMAND} -S ${_src} -B ${WORK}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${WORK}/prefix)
else()
  run(${CMAKE_COMMAND} -S ${_src} -B ${WORK}/build -DCMAKE_CXX_COMPILER=${CXX}
      -DLBDEM_SUBDIRECTORY=${LBDEM_SOURCE})
endif()
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/consumer)
