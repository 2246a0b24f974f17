# Hostile files: scans, streams, manifests, bags, penalty files.
