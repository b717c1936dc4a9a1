# The robot component; see its issue. Sources are added as the component lands.
