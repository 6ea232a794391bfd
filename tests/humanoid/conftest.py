"""Registers the ``integration`` marker of the humanoid tests (no fixtures or helpers here)."""


def pytest_configure(config):
    config.addinivalue_line("markers", "integration: needs the optional humanoid extra (real models)")
