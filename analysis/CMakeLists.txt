# The analysis binaries: one per figure of the study (analysis/README in figures/README.md).
# superdem_analysis holds the reading, reduction and plotting code; each figure's main() is a
# few lines. The binaries sit in <build>/analysis/, where `superdem figures` looks for them
# (beside its own executable, then in analysis/ beside it).
add_library(superdem_analysis STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/results.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/stats.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fig1.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fig2.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fig3.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fig45_shear.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fig4.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fig5.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fidelity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/figure_main.cpp)
target_include_directories(superdem_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(superdem_analysis PUBLIC superdem_lib)

foreach(fig fig1 fig2 fig3 fig4 fig5 fidelity)
  add_executable(superdem-${fig} ${CMAKE_CURRENT_SOURCE_DIR}/${fig}_main.cpp)
  target_link_libraries(superdem-${fig} PRIVATE superdem_analysis)
endforeach()

# The slow μ(I) test takes a speed's point as the figures do (seed_mean).
if(TARGET superdem_slow_tests)
  target_link_libraries(superdem_slow_tests PRIVATE superdem_analysis)
endif()

# The unit tests (tests/unit/test_analysis_*.cpp) call the library directly and run the binaries.
if(TARGET superdem_unit_tests)
  target_link_libraries(superdem_unit_tests PRIVATE superdem_analysis)
  target_compile_definitions(superdem_unit_tests PRIVATE
    SUPERDEM_FIG2_BINARY="$<TARGET_FILE:superdem-fig2>"
    SUPERDEM_FIG3_BINARY="$<TARGET_FILE:superdem-fig3>"
    SUPERDEM_FIG4_BINARY="$<TARGET_FILE:superdem-fig4>"
    SUPERDEM_FIG5_BINARY="$<TARGET_FILE:superdem-fig5>"
    SUPERDEM_FIDELITY_BINARY="$<TARGET_FILE:superdem-fidelity>")
  add_dependencies(superdem_unit_tests superdem-fig2 superdem-fig3 superdem-fig4 superdem-fig5
    superdem-fidelity)
  # `superdem figures` (run by the unit tests) runs superdem-fig1 too, which runs the renderer.
  add_dependencies(superdem_unit_tests superdem-fig1)
  if(TARGET superdem-render)
    add_dependencies(superdem_unit_tests superdem-render)
  endif()
endif()

# Fig. 1's test (tests/validation/test_fig1.cpp) runs superdem-fig1, which runs superdem-render
# (a separate program: fig1.hpp says why), and reads the PNGs back with the renderer's reader.
if(TARGET superdem_validation_tests AND TARGET superdem-render)
  target_link_libraries(superdem_validation_tests PRIVATE superdem_render)
  target_compile_definitions(superdem_validation_tests PRIVATE
    SUPERDEM_FIG1_BINARY="$<TARGET_FILE:superdem-fig1>"
    SUPERDEM_RENDER_BINARY="$<TARGET_FILE:superdem-render>")
  add_dependencies(superdem_validation_tests superdem-fig1 superdem-render)
endif()
