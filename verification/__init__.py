"""The verification catalogue: analytical solutions (verification.analytical), cases and the report."""
