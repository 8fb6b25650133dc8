"""`python -m adapter ...`: see `adapter.cli`."""

from adapter.cli import main

raise SystemExit(main())
