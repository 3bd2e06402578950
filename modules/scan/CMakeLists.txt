# owned by the scan module (in progress)
