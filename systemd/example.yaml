# panelbridge panel file (stub: this package was built without example panels).
# Copy an example from /usr/share/panelbridge/examples/ to /etc/panelbridge/NAME.yaml, then
#   systemctl enable --now panelbridge@NAME.service
