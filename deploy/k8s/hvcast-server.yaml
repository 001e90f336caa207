# hvcast-server on Kubernetes GPU nodes: one GPU per replica, native gRPC probes, the API token
# from a Secret, /metrics for Prometheus. Each pod's name becomes its --replica-id (HVCAST_REPLICA_ID
# from the downward API), which the proxy (hvcast-proxy.yaml) routes shared sessions by; so the
# replicas are a StatefulSet with a headless Service, giving each a stable name and address.
apiVersion: v1
kind: Secret
metadata:
  name: hvcast-api-token
type: Opaque
stringData:
  token: change-me-to-a-long-random-string
---
apiVersion: v1
kind: Service
metadata:
  name: hvcast-replicas
  labels: {app: hvcast-server}
spec:
  clusterIP: None  # headless: hvcast-server-0.hvcast-replicas, hvcast-server-1.hvcast-replicas, ...
  selector: {app: hvcast-server}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc}
    - {name: metrics, port: 9464, targetPort: metrics}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: hvcast-server
  labels: {app: hvcast-server}
spec:
  serviceName: hvcast-replicas
  replicas: 2
  podManagementPolicy: Parallel
  selector:
    matchLabels: {app: hvcast-server}
  template:
    metadata:
      labels: {app: hvcast-server}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: hvcast-server
          image: hvcast-server:latest  # built by deploy/image.sh; push it to your registry
          imagePullPolicy: IfNotPresent
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9464}
          env:
            - {name: HVCAST_LISTEN, value: "0.0.0.0:50051"}
            - {name: HVCAST_METRICS_LISTEN, value: "0.0.0.0:9464"}
            - {name: HVCAST_BACKEND, value: auto}
            - {name: HVCAST_API_TOKEN_FILE, value: /run/secrets/hvcast/token}
            - name: HVCAST_REPLICA_ID
              valueFrom:
                fieldRef: {fieldPath: metadata.name}
          volumeMounts:
            - {name: api-token, mountPath: /run/secrets/hvcast, readOnly: true}
          resources:
            requests: {cpu: "4", memory: 8Gi}
            limits: {nvidia.com/gpu: 1, memory: 32Gi}
          readinessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 30
            periodSeconds: 10
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
      volumes:
        - name: api-token
          secret: {secretName: hvcast-api-token}
