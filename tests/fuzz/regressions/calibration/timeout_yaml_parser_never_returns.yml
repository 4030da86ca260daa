%YAML:1.
 -e-
4
4