#!/usr/bin/env bash
# Installs every Debian 12 package that motioncue's build, tests and tools need.
# Run as root on a fresh Debian 12 (bookworm) machine. Idempotent.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools  # DDS middleware + IDL generator
  libeigen3-dev libyaml-cpp-dev                            # linear algebra, configuration
  libgtest-dev libgmock-dev googletest libbenchmark-dev    # tests and benchmarks
  clang-format tmux procps                                 # formatting, console tests, ps
  libxml2-utils                                            # xmllint: the QoS XML is checked
  openssl                                                  # deploy/security/make-pki.sh
  libssl-dev libtinyxml2-dev                               # credential diagnostics
  libfmt-dev                                               # formatting into fixed buffers
  nlohmann-json3-dev libcpp-httplib-dev libjs-dygraphs     # the browser station: JSON, HTTP, plots
  systemd iproute2 util-linux                              # unit checks, namespaces as computers
  python3 python3-matplotlib python3-numpy                 # evaluation plots (motioncue-omct)
)

bash "$(dirname "$0")/apt-install.sh" "${packages[@]}"
echo "motioncue dependencies present: ${packages[*]}"
