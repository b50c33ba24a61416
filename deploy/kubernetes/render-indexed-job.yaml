# deploy/kubernetes/render-indexed-job.yaml — renders a job list with `phong batch` as a Kubernetes Indexed Job
# (issue 20; docs/batch.md, "On a cluster"). Pod I of the Job renders shard I of N of the list's (job, view)
# pairs: Kubernetes sets JOB_COMPLETION_INDEX=I in each pod and phong reads it with --shards N, so the N pods
# together write exactly the files of one unsharded run into /data/out.
#
#   kubectl apply -f deploy/kubernetes/render-indexed-job.yaml     # the volume claim and the Job
#   (copy jobs.jsonl and its meshes or scenes into the volume, e.g. with a helper pod and kubectl cp)
#   kubectl get job phong-batch -w ; kubectl logs -l job-name=phong-batch --prefix
#   kubectl delete job phong-batch                                 # the outputs stay on the volume
#
# To change N, the number of shards: set completions AND the --shards argument to the same N; parallelism is
# how many pods run at once (at most N). Each pod runs with --resume, so a pod that is evicted or pre-empted
# and started again skips the views already written and checked against the manifest.
#
# Needs Kubernetes 1.29 or later for backoffLimitPerIndex and podReplacementPolicy (beta and on by default in
# 1.29, stable in 1.33 and 1.34); podFailurePolicy is stable since 1.31 (beta, on, since 1.26). On an older
# cluster delete those three fields: Indexed Jobs themselves are stable since 1.24.
#
# The image: any image with phong on its PATH (no official one yet), e.g. a Debian 12 image in which phong was
# built and installed with `make install PREFIX=/usr/local` (docs/library.md).
---
# The shared volume: every pod reads /data/jobs.jsonl and writes /data/out. Pods on several nodes need a
# ReadWriteMany storage class (NFS, CephFS, a cloud file store); with ReadWriteOnce they must share one node.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: phong-data
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 50Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: phong-batch
spec:
  completionMode: Indexed   # pod I gets JOB_COMPLETION_INDEX=I, from 0 to completions - 1
  completions: 8            # N, the number of shards: the same N as --shards below
  parallelism: 8            # pods at once
  # A failing pod is retried (with --resume) up to twice for its own index, without using up the others'
  # retries; the Job fails once more than 2 indexes have failed for good.
  backoffLimitPerIndex: 2
  maxFailedIndexes: 2
  # A pod that was evicted or pre-empted (condition DisruptionTarget) is started again without counting as
  # a failure: --resume makes that cheap.
  podFailurePolicy:
    rules:
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  # A replacement pod starts only after the old one has stopped: never two pods writing the same shard.
  podReplacementPolicy: Failed
  template:
    spec:
      restartPolicy: Never  # required by backoffLimitPerIndex and podFailurePolicy
      containers:
        - name: phong
          image: phong:latest  # replace with your image
          command: ["phong"]
          # --threads: as many as the CPU limit (rounded up to whole CPUs), not one per core of the node,
          # which is what phong would otherwise start. Add "--progress", "json" for one JSON line a second
          # in the pod's log.
          args: ["batch", "/data/jobs.jsonl", "-o", "/data/out", "--shards", "8", "--resume",
                 "--threads", "$(PHONG_THREADS)"]
          env:
            - name: PHONG_THREADS
              valueFrom:
                resourceFieldRef:
                  resource: limits.cpu
                  divisor: "1"
          resources:
            requests:
              cpu: "4"
              memory: 4Gi
            limits:
              cpu: "4"
              memory: 4Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: phong-data
