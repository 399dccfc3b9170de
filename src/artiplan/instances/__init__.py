"""Planning instances: the frozen :class:`Instance`, its JSON file, the generator and suites."""

from artiplan.instances.files import (
    DOMAIN_FILE,
    INSTANCE_FILE,
    PROBLEM_FILE,
    load_instance,
    save_instance,
    write_instance_files,
    write_suite,
)
from artiplan.instances.generator import (
    MEAN_DEG,
    SIGMA_DEG,
    cap_suite,
    generate_instance,
    instance_name,
    paper_suite,
    sample_configuration,
)
from artiplan.instances.instance import Instance
from artiplan.instances.jsonio import FORMAT, VERSION

__all__ = [
    "DOMAIN_FILE",
    "FORMAT",
    "INSTANCE_FILE",
    "MEAN_DEG",
    "PROBLEM_FILE",
    "SIGMA_DEG",
    "VERSION",
    "Instance",
    "cap_suite",
    "generate_instance",
    "instance_name",
    "load_instance",
    "paper_suite",
    "sample_configuration",
    "save_instance",
    "write_instance_files",
    "write_suite",
]
