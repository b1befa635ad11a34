# Tokens for the server (file `tokens`: TOKEN ROLE [NAME] per line) and the workers' own token.
# Replace the values before applying (or create the secret with kubectl create secret generic).
apiVersion: v1
kind: Secret
metadata:
  name: furrow-tokens
type: Opaque
stringData:
  tokens: |
    replace-client-token client engineers
    replace-worker-token worker pool
    replace-admin-token admin ops
  worker-token: replace-worker-token
