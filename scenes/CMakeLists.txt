# scenes: see its module helper; targets are added as the module lands.
