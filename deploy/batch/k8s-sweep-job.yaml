# A partus sweep as a Kubernetes Indexed Job: one completion per case. Set `completions` to the
# number of cases, mount the sweep spec and a shared results volume, then run
# `partus sweep /sweep/spec.json --collect` once the Job has completed.
apiVersion: batch/v1
kind: Job
metadata:
  name: partus-sweep
spec:
  completionMode: Indexed
  completions: 6          # cases in the sweep
  parallelism: 6
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: partus
          image: partus:latest   # built from deploy/Containerfile
          command: ["partus", "sweep", "/sweep/spec.json", "--index", "$(JOB_COMPLETION_INDEX)"]
          resources:
            requests: {cpu: "1", memory: "512Mi"}
            limits: {cpu: "1", memory: "1Gi"}
          volumeMounts:
            - {name: spec, mountPath: /sweep}
            - {name: results, mountPath: /results}
      volumes:
        - name: spec
          configMap: {name: partus-sweep-spec}   # spec.json with "out_dir": "/results"
        - name: results
          persistentVolumeClaim: {claimName: partus-results}
