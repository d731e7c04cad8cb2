# systemd: unit, sysusers and udev files (installed; no code).
