"""The frozen evaluation manifests of the built-in scenes (installed as ``exploreai.manifests``)."""
