# settling_sphere: a sphere settling in a closed box after ten Cate et al. 2002 (cases E1-E4).
# One translation unit per scheme family: each instantiates its scheme for every real type and
# collision, and they compile in parallel.
add_executable(settling_sphere main.cpp scheme_nt.cpp scheme_superposition.cpp scheme_bb.cpp
               scheme_paper.cpp)
target_link_libraries(settling_sphere PRIVATE lbdem::lbdem lbdem_project_options)
