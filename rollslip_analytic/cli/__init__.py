"""The ``rollslip`` command line: one module per subcommand, the shared fault
handling and option types in :mod:`.common`, the entry point in :mod:`.main`.
"""
