# glparity's sweep as a Kubernetes Indexed Job of 4 completions writing to a shared
# volume, then a Job that merges the shards and compares them with the baseline.
# docs/ci-recipes.md explains it; the test CiRecipes.RunAsTheyAreWritten runs these
# commands with the variables Kubernetes sets.
apiVersion: batch/v1
kind: Job
metadata:
  name: glparity-sweep
spec:
  completions: 4
  parallelism: 4
  completionMode: Indexed
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: registry.example/glparity:latest
          env:
            # JOB_COMPLETION_INDEX (0-based) is set by Kubernetes; the total is ours.
            - name: GLP_SHARD_COUNT
              value: "4"
            - name: GLP_SEED
              value: "20261222"
          command: ["/bin/sh", "-c"]
          args:
            - glparity sweep --random 300 --seed "$GLP_SEED" --jobs 2 --out "/results/shard-$JOB_COMPLETION_INDEX" --allow-known-deviations || test $? -eq 1
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: glparity-results
---
apiVersion: batch/v1
kind: Job
metadata:
  name: glparity-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/glparity:latest
          command: ["/bin/sh", "-c"]
          args:
            - glparity merge /results/shard-*/ --out /results/merged --junit /results/merged/junit.xml --csv /results/merged/sweep.csv --baseline /baseline/glparity-failures.csv
          volumeMounts:
            - name: results
              mountPath: /results
            - name: baseline
              mountPath: /baseline
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: glparity-results
        - name: baseline
          configMap:
            name: glparity-baseline
