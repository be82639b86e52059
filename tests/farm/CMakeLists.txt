# farm/ recipes against real schedulers: a single-node Slurm started by
# scripts/slurm-local.sh, and the Open Job Description CLI running the template locally.
foreach(recipe slurm openjd)
  add_test(NAME farm_${recipe}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${recipe}_test.sh $<TARGET_FILE:gabortrace> ${PROJECT_SOURCE_DIR})
  set_tests_properties(farm_${recipe} PROPERTIES TIMEOUT 300 LABELS farm)
endforeach()
