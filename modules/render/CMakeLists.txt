# owned by the render module
