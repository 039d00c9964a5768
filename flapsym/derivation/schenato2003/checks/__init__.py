"""schenato2003's catalogue checks, one module per physical idea; verification.build_catalogue
calls them in the paper's order."""
