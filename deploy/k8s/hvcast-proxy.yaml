# The gRPC proxy in front of the replicas (nginx, deploy/nginx/README.md): private work spread,
# shared sessions routed to the replica named in their id. Its configuration is what
# deploy/nginx/make-config.sh writes for the StatefulSet's pods; regenerate it when the replica
# count changes:
#   bash deploy/nginx/make-config.sh 0.0.0.0:50051 \
#     hvcast-server-0=hvcast-server-0.hvcast-replicas:50051 \
#     hvcast-server-1=hvcast-server-1.hvcast-replicas:50051 > hvcast.conf
#   kubectl create configmap hvcast-proxy --from-file=hvcast.conf --dry-run=client -o yaml | kubectl apply -f -
apiVersion: apps/v1
kind: Deployment
metadata:
  name: hvcast-proxy
  labels: {app: hvcast-proxy}
spec:
  replicas: 1
  selector:
    matchLabels: {app: hvcast-proxy}
  template:
    metadata:
      labels: {app: hvcast-proxy}
    spec:
      containers:
        - name: nginx
          image: nginx:1.22
          ports:
            - {name: grpc, containerPort: 50051}
          volumeMounts:
            - {name: config, mountPath: /etc/nginx/conf.d, readOnly: true}
          resources:
            requests: {cpu: 500m, memory: 128Mi}
          readinessProbe:
            tcpSocket: {port: 50051}
            periodSeconds: 5
      volumes:
        - name: config
          configMap: {name: hvcast-proxy}
---
apiVersion: v1
kind: Service
metadata:
  name: hvcast
  labels: {app: hvcast-proxy}
spec:
  type: LoadBalancer  # or ClusterIP behind your ingress
  selector: {app: hvcast-proxy}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc}
