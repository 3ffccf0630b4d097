# glparity's sweep split over 4 GitLab CI jobs (parallel:), merged, and compared with the
# baseline kept in the repository. docs/ci-recipes.md explains it; the test
# CiRecipes.RunAsTheyAreWritten runs these scripts with the variables GitLab sets.
variables:
  # One seed per pipeline: every shard draws the same random states.
  GLP_SWEEP: "--random 300 --seed $CI_PIPELINE_ID --jobs 2"

glparity-sweep:
  stage: test
  parallel: 4
  script:
    # The shard comes from CI_NODE_INDEX / CI_NODE_TOTAL (1-based); the first line says so.
    - glparity sweep $GLP_SWEEP --out "shard-$CI_NODE_INDEX" --allow-known-deviations || test $? -eq 1
  artifacts:
    when: always
    paths:
      - shard-*/

glparity-merge:
  stage: deploy
  needs: [glparity-sweep]
  script:
    - glparity merge shard-*/ --out merged --junit merged/junit.xml --csv merged/sweep.csv --baseline ci/glparity-failures.csv
  artifacts:
    when: always
    paths:
      - merged/
    reports:
      junit: merged/junit.xml
