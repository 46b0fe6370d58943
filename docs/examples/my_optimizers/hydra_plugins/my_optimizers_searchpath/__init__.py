"""Hydra finds this plugin in the ``hydra_plugins`` namespace and adds the package's configs to the search path."""

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin


class MyOptimizersSearchPath(SearchPathPlugin):
    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        search_path.append(provider="my-optimizers", path="pkg://my_optimizers.conf")
