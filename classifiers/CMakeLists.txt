# classifiers/: inference in the core, training on the host (later issues).
