# wayguide::io → wayguide::config / wayguide::scenario / wayguide::app (the io split).
# Apply with: sed -i -E -f rename.sed FILES
# include paths
s#wayguide/io/(yaml_util|atomic_file|subprocess)\.hpp#wayguide/config/\1.hpp#g
s#wayguide/io/(scenario|guidance_registry|model_file)\.hpp#wayguide/scenario/\1.hpp#g
s#wayguide/io/(run|results|result_folder|interrupt|campaign|campaign_shards)\.hpp#wayguide/app/\1.hpp#g
s#src/io/(yaml_util|atomic_file|subprocess)\.cpp#src/config/\1.cpp#g
s#src/io/(scenario|guidance_registry|model_file|disturbance_config)\.cpp#src/scenario/\1.cpp#g
s#src/io/(run|results|result_folder|interrupt|campaign|campaign_shards|helper_scripts)\.cpp#src/app/\1.cpp#g
# config
s/\bio::(ConfigError|YamlMap|load_yaml_file|first_invalid_utf8|parse_yaml_text|reject_duplicate_keys|parse_number|write_file_atomically|write_files_together|ensure_writable_directory|remove_stale_temporaries|WriteGuard|close_write_gate|SpawnOptions|run_program|format_number)\b/config::\1/g
# scenario
s/\bio::(ScenarioLimits|Scenario|read_measurement|load_scenario|parse_scenario_node|parse_scenario|paper_scenario|build_disturbance_term|build_disturbance|allow_extra_scenario_key|GuidanceContext|GuidanceBuilder|GuidanceRegistry|IdentifiedModel|load_model_file)\b/scenario::\1/g
# app
s/\bio::(guidance_context|run_guidance|RunOptions|run_and_write|foreign_to_run_results|make_figures|make_campaign_report|environment_json|TimeseriesRecorder|timeseries_columns|measured_timeseries_columns|metrics_json|SummaryRow|summary_markdown|summary_csv|kIncompleteMarker|ForeignEntryFinder|is_leftover_of_a_writer|ResultFolder|install_interrupt_handling|InterruptCleanup|RandomVector|InitialConditionDraws|kDefaultMaxCampaignRuns|CampaignRun|CampaignCombination|Campaign|load_campaign|parse_campaign|set_yaml_path|scale_yaml_path|campaign_columns|CampaignRowResult|run_campaign_entry|CampaignOptions|CampaignSummary|run_campaign_shard|run_campaign_in_processes|run_campaign|ShardSpec|parse_shard|in_shard|campaign_hash|campaign_shard|MergeSummary|merge_campaign_shards|helper_script)\b/app::\1/g
