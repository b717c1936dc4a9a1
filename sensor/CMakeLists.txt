# The sensor component; see its issue. Sources are added as the component lands.
