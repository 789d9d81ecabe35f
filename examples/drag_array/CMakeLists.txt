# drag_array: Stokes drag on a sphere in a periodic simple cubic array against Zick & Homsy 1982.
# One translation unit per scheme family: each instantiates its scheme for every real type,
# collision, weighting and coverage, and they compile in parallel.
add_executable(drag_array main.cpp scheme_nt.cpp scheme_superposition.cpp scheme_mechsys.cpp
               scheme_bb.cpp scheme_paper.cpp)
target_link_libraries(drag_array PRIVATE lbdem::lbdem lbdem_project_options)
