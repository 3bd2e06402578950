# owned by the builders module
